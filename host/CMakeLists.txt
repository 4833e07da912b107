# host/ — streaming to real panels from Linux: spidev + libgpiod on single-board computers, and USB through
# libusb-1.0 (FT232H USB-to-SPI bridges, GUD displays). Every transport is a glint::host::HostBus, so the
# core's panel drivers run over any of them unchanged.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)

add_library(glint_host INTERFACE)
target_include_directories(glint_host INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(glint_host INTERFACE glint::core)
