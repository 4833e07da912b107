# Cross toolchain for glint firmware: arm-none-eabi GCC, Cortex-M, soft-float ABI (the FPU is never used),
# freestanding C++ without exceptions or RTTI, no heap, each function and object in its own section so the
# linker drops whatever a scene does not use.
#
#   cmake -S firmware -B build/m0plus --toolchain cmake/toolchain-arm-none-eabi.cmake -DGLINT_CPU=cortex-m0plus
#
# GLINT_CPU: cortex-m0 or cortex-m0plus (ARMv6-M; the M0 is the micro:bit's nRF51), cortex-m3 or cortex-m4
# (ARMv7-M; the M4's FPU stays off: -mfloat-abi=soft).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no C library to link a test program against

set(GLINT_CPU cortex-m0plus CACHE STRING "Cortex-M core: cortex-m0, cortex-m0plus, cortex-m3 or cortex-m4")
set_property(CACHE GLINT_CPU PROPERTY STRINGS cortex-m0 cortex-m0plus cortex-m3 cortex-m4)

set(glint_target_flags "-mcpu=${GLINT_CPU} -mthumb -mfloat-abi=soft")
set(CMAKE_C_FLAGS_INIT "${glint_target_flags} -ffreestanding -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${glint_target_flags} -ffreestanding -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${glint_target_flags} -nostdlib -nostartfiles -Wl,--gc-sections")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
