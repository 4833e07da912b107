# tests/mcu — the benchmark firmware (firmware/apps/bench.cpp) on QEMU's mps2-an385: exact instructions per
# frame of the standard scene (sim/scenes/standard.toml; Phong with specular n = 32: standard_specular.toml),
# for ARMv7-M (Cortex-M3) and ARMv6-M (Cortex-M0+ code, counted on QEMU's M3 core), each frame's checksum
# equal to the host's. The figures go to the reports (group "mcu") and from there into the README.
#
#   mcu.<cpu>.<config>   one benchmark image under -icount; fails on a checksum that differs from the host's, or
#                        on more instructions per frame than 1.05 x tests/baseline/mcu.csv's (the regression guard)
#   mcu.profile          tests/mcu/profile.py (where an image's instructions go, per function) on one image
find_program(GLINT_QEMU_ARM qemu-system-arm REQUIRED)
find_program(GLINT_ARM_NM arm-none-eabi-nm REQUIRED)
find_package(Python3 COMPONENTS Interpreter REQUIRED)
include(ExternalProject)

set(baked_dir ${CMAKE_CURRENT_BINARY_DIR}/baked)
file(MAKE_DIRECTORY ${baked_dir})
# name : scene : shading : bake options : label. The standard scene is defined with a 16-bit z-buffer (as the
# peers draw it); the baker leaves it out for a single convex culled object, which `gouraud_no_z` shows.
# `edges*` are cross-checks rather than benchmarks: spans cut by every side of the window and hidden by the
# depth test, which the standard scene has none of, drawn by the same walks (their checksums must equal too):
# edges.toml's two lights take Gouraud's channel-by-channel walk and Phong's exact weights per pixel,
# edges_ramp.toml's one the colour ramp's walk and Phong's runs through the ramp; flat, the firmware's call per
# pixel behind the depth test (the host draws flat through a ramp of one entry: detail::flat_as_ramp);
# wide_phong.toml's spans longer than a Phong run, which the cores walk in different ways (PhongSpans::unit_rows
# where a 64-bit product is one instruction).
set(configs
  "flat:standard:flat:--depth-buffer:flat, z-buffer"
  "gouraud:standard:gouraud:--depth-buffer:Gouraud, z-buffer"
  "gouraud_no_z:standard:gouraud::Gouraud, no z-buffer (as baked)"
  "phong:standard_specular:phong:--depth-buffer:Phong + specular n = 32, z-buffer"
  "edges:edges:gouraud:--depth-buffer:Gouraud, z-buffer, spans clipped and occluded (edges.toml)"
  "edges_ramp:edges_ramp:gouraud:--depth-buffer:Gouraud through colour ramps, spans clipped and occluded (edges_ramp.toml)"
  "edges_flat:edges:flat:--depth-buffer:flat, z-buffer, spans clipped and occluded (edges.toml)"
  "edges_phong:edges:phong:--depth-buffer:Phong, two lights, spans clipped and occluded (edges.toml)"
  "edges_ramp_phong:edges_ramp:phong:--depth-buffer:Phong through colour ramps, spans clipped and occluded (edges_ramp.toml)"
  "wide_phong:wide_phong:phong:--depth-buffer:Phong + specular, spans wider than a run and clipped (wide_phong.toml)")
set(frames 2)
# Issue 5's targets, instructions per frame of the whole frame (its M0 figures on the ARMv6-M image).
set(target_cortex-m3_gouraud 1200000)
set(target_cortex-m0plus_gouraud 2400000)
set(target_cortex-m3_phong 2500000)
# The header of the README's table; each test writes one row (mcu_bench.py).
file(WRITE ${GLINT_REPORT_DIR}/mcu.0_header.txt
     "| core | configuration | drawn as | instructions per frame | each frame | checksum | RAM: colour + depth / image |\n"
     "|---|---|---|---:|---|---|---|\n")
set(bench_scenes "")
set(headers "")
foreach(c IN LISTS configs)
  string(REPLACE ":" ";" f "${c}")
  list(GET f 0 name)
  list(GET f 1 scene)
  list(GET f 2 shading)
  list(GET f 3 options)
  separate_arguments(options)
  add_custom_command(OUTPUT ${baked_dir}/bench_${name}.hpp
                     COMMAND glint-sim bake ${PROJECT_SOURCE_DIR}/sim/scenes/${scene}.toml -o ${baked_dir}/bench_${name}.hpp
                             --frames ${frames} --name ${name} --shading ${shading} ${options}
                     DEPENDS glint-sim ${PROJECT_SOURCE_DIR}/sim/scenes/${scene}.toml
                     COMMENT "Baking ${scene}.toml (${shading}) for the benchmark")
  list(APPEND headers ${baked_dir}/bench_${name}.hpp)
  list(APPEND bench_scenes "${name}=${baked_dir}/bench_${name}.hpp")
endforeach()
add_custom_target(mcu_baked ALL DEPENDS ${headers})
string(REPLACE ";" "|" scene_list "${bench_scenes}")

foreach(cpu cortex-m3 cortex-m0plus)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${cpu})
  ExternalProject_Add(mcu_bench_${cpu}
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${dir}
    LIST_SEPARATOR |
    CMAKE_ARGS --toolchain ${PROJECT_SOURCE_DIR}/cmake/toolchain-arm-none-eabi.cmake -DGLINT_CPU=${cpu} -DCMAKE_BUILD_TYPE=MinSizeRel
               -DGLINT_BENCH_SCENES=${scene_list} -DGLINT_BENCH_FRAMES=${frames}
    INSTALL_COMMAND ""
    BUILD_ALWAYS TRUE
    DEPENDS mcu_baked)
  set(core_cortex-m3 "Cortex-M3 (ARMv7-M)")
  set(core_cortex-m0plus "Cortex-M0+ (ARMv6-M)")
  foreach(c IN LISTS configs)
    string(REPLACE ":" ";" f "${c}")
    list(GET f 0 name)
    list(GET f 1 scene)
    list(GET f 2 shading)
    list(GET f 3 options)
    list(GET f 4 label)
    # Baked without --depth-buffer the standard scene has none (a single convex culled object).
    set(depth none)
    if(options MATCHES "--depth-buffer")
      set(depth z)
    endif()
    # The whole frame in RAM, and the same in bands of 16 rows (its checksum taken band by band).
    foreach(variant "" "_band16")
      set(kind "whole frame")
      set(band 0)
      if(variant)
        set(kind "bands of 16 rows")
        set(band 16)
      endif()
      add_test(NAME mcu.${cpu}.${name}${variant}
               COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mcu_bench.py --qemu ${GLINT_QEMU_ARM}
                       --elf ${dir}/firmware/apps/bench_${name}${variant}.elf --sim $<TARGET_FILE:glint-sim>
                       --scene ${PROJECT_SOURCE_DIR}/sim/scenes/${scene}.toml --shading ${shading} --nm ${GLINT_ARM_NM}
                       --core "${core_${cpu}}" --config "${label}" --frame-kind "${kind}"
                       --report ${GLINT_REPORT_DIR}/mcu.${cpu}.${name}${variant}.txt --timeout 300
                       --csv ${GLINT_REPORT_DIR}/mcu.${cpu}.${name}${variant}.csv --cpu ${cpu} --name ${name}${variant}
                       --band ${band} --depth ${depth} --baseline ${PROJECT_SOURCE_DIR}/tests/baseline/mcu.csv
                       --target 0${target_${cpu}_${name}${variant}})
      set_tests_properties(mcu.${cpu}.${name}${variant} PROPERTIES TIMEOUT 400)
    endforeach()
  endforeach()
endforeach()

# The profiler (tests/mcu/profile.py) on one image: it runs, lists functions with their execution counts and
# annotates one function's instructions with theirs.
add_test(NAME mcu.profile
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/profile.py ${CMAKE_CURRENT_BINARY_DIR}/cortex-m3/firmware/apps/bench_flat.elf
                 --qemu ${GLINT_QEMU_ARM} --nm ${GLINT_ARM_NM} --top 3 --annotate glint_board_main)
set_tests_properties(mcu.profile PROPERTIES TIMEOUT 300 FAIL_REGULAR_EXPRESSION "Traceback"
                     PASS_REGULAR_EXPRESSION "instructions executed\n.*%  .*\n +count +[0-9,]+ x.*glint_board_main[^\n]*:\n +[1-9][0-9,]*  [0-9a-f]+: ")
