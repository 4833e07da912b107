# tests/host — the Linux and USB transports (host/) with the real libraries against emulated devices:
# umockdev's spidev emulation and USB pcap replay (TESTRIGS §4), a recording GPIO implementation for the
# control lines, and the panel emulators of sim/ for what the bytes show.
find_program(GLINT_UMOCKDEV_RUN umockdev-run)
if(NOT GLINT_UMOCKDEV_RUN)
  message(FATAL_ERROR "tests/host needs umockdev-run (Debian: apt-get install umockdev, or .ci/install-deps)")
endif()

# ---- spidev (SpidevBus, GpiodLines): test_spidev.cpp
# The expected bytes are what glint's drivers send for a scene (glint-sim render --stream); spidev_script.py
# turns each record into umockdev's spidev script, plus the device description and, for the wrong-byte test,
# a script with byte GLINT_SPIDEV_CORRUPT_AT inverted (in the ST7789's pixel data).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(spidev_data ${CMAKE_CURRENT_BINARY_DIR}/spidev)
set(spidev_scene ${PROJECT_SOURCE_DIR}/sim/scenes/standard.toml)
set(spidev_generator ${CMAKE_CURRENT_SOURCE_DIR}/spidev_script.py)
set(GLINT_SPIDEV_CORRUPT_AT 60000)
file(MAKE_DIRECTORY ${spidev_data})
set(spidev_files)
foreach(panel st7789_240x240 ssd1306_128x64)
  add_custom_command(OUTPUT ${spidev_data}/${panel}.rec
                     COMMAND glint-sim render ${spidev_scene} --panel ${panel} --stream ${spidev_data}/${panel}.rec
                     DEPENDS glint-sim ${spidev_scene}
                     COMMENT "Recording the ${panel} driver's bus traffic")
  add_custom_command(OUTPUT ${spidev_data}/${panel}.ioctl
                     COMMAND ${Python3_EXECUTABLE} ${spidev_generator} ${spidev_data}/${panel}.rec --script ${spidev_data}/${panel}.ioctl
                     DEPENDS ${spidev_data}/${panel}.rec ${spidev_generator}
                     COMMENT "umockdev spidev script for ${panel}")
  list(APPEND spidev_files ${spidev_data}/${panel}.ioctl)
endforeach()
add_custom_command(OUTPUT ${spidev_data}/st7789_240x240_wrong_byte.ioctl ${spidev_data}/spidev0.0.umockdev
                   COMMAND ${Python3_EXECUTABLE} ${spidev_generator} ${spidev_data}/st7789_240x240.rec
                           --script ${spidev_data}/st7789_240x240_wrong_byte.ioctl --corrupt-at ${GLINT_SPIDEV_CORRUPT_AT}
                           --device ${spidev_data}/spidev0.0.umockdev --node /dev/spidev0.0
                   DEPENDS ${spidev_data}/st7789_240x240.rec ${spidev_generator}
                   COMMENT "umockdev spidev device and a script with one wrong byte")
list(APPEND spidev_files ${spidev_data}/st7789_240x240_wrong_byte.ioctl ${spidev_data}/spidev0.0.umockdev)
add_custom_target(spidev_test_data DEPENDS ${spidev_files})

add_executable(test_spidev test_spidev.cpp strict_main.cpp)
target_link_libraries(test_spidev PRIVATE glint_host_linux glint_panel GTest::gtest)  # own main()
glint_warnings(test_spidev)
add_dependencies(test_spidev spidev_test_data)

# Outside umockdev: the transfer seam, the option checks, real opens that must fail, libgpiod's errors.
add_test(NAME host.spidev.seam COMMAND test_spidev --gtest_filter=SpidevSeam.*:SpidevDefaults.*)
add_test(NAME host.spidev.open COMMAND test_spidev --gtest_filter=SpidevOpen.*:GpiodLines.*)
# Under umockdev-run: the kernel-interface code against the emulated /dev/spidev0.0. The sanitizer build's
# runtime would refuse to start behind umockdev's LD_PRELOAD library without verify_asan_link_order=0.
set(spidev_umockdev ${GLINT_UMOCKDEV_RUN} -d ${spidev_data}/spidev0.0.umockdev)
foreach(panel st7789_240x240 ssd1306_128x64)
  add_test(NAME host.spidev.umockdev.${panel}
           COMMAND ${spidev_umockdev} -i /dev/spidev0.0=${spidev_data}/${panel}.ioctl
                   -- $<TARGET_FILE:test_spidev> --gtest_filter=SpidevUmockdev.ReplaysRecord)
  set_tests_properties(host.spidev.umockdev.${panel} PROPERTIES
                       ENVIRONMENT "GLINT_SPIDEV_RECORD=${spidev_data}/${panel}.rec;GLINT_SPIDEV_SCRIPT=${spidev_data}/${panel}.ioctl;GLINT_SPIDEV_PANEL=${panel};ASAN_OPTIONS=verify_asan_link_order=0")
endforeach()
add_test(NAME host.spidev.umockdev.wrong_byte
         COMMAND ${spidev_umockdev} -i /dev/spidev0.0=${spidev_data}/st7789_240x240_wrong_byte.ioctl
                 -- $<TARGET_FILE:test_spidev> --gtest_filter=SpidevUmockdev.WrongByteFails)
set_tests_properties(host.spidev.umockdev.wrong_byte PROPERTIES
                     ENVIRONMENT "GLINT_SPIDEV_RECORD=${spidev_data}/st7789_240x240.rec;GLINT_SPIDEV_SCRIPT=${spidev_data}/st7789_240x240_wrong_byte.ioctl;GLINT_SPIDEV_PANEL=st7789_240x240;GLINT_SPIDEV_CORRUPT_AT=${GLINT_SPIDEV_CORRUPT_AT};ASAN_OPTIONS=verify_asan_link_order=0")

# ---- GUD displays (GudDisplay): test_gud.cpp
# gud_capture.py writes, from the GUD protocol and two turntable frames of the standard scene, each case's
# device (.umockdev), its usbmon capture (.pcap, via usb_pcap.py) and what the test checks besides the replay
# (.expect). usb_pcap.write_umockdev puts the device at this sysfs path; the generator checks it is still so.
set(gud_data ${CMAKE_CURRENT_BINARY_DIR}/gud)
set(gud_sysfs /sys/devices/pci0000:00/0000:00:14.0/usb1/1-1)
set(gud_generator ${CMAKE_CURRENT_SOURCE_DIR}/gud_capture.py)
set(gud_cases stream:Stream stream_sized:StreamSized mono:Mono full_update:FullUpdate bad_magic:BadMagic
              bad_version:BadVersion size_not_offered:SizeNotOffered status_error:StatusError stall:Stall
              unplug:Unplug truncated_control:TruncatedControl truncated_bulk:TruncatedBulk)
file(MAKE_DIRECTORY ${gud_data})
add_custom_command(OUTPUT ${gud_data}/frame0.raw ${gud_data}/frame1.raw
                   COMMAND glint-sim render ${PROJECT_SOURCE_DIR}/sim/scenes/standard.toml --frame 0 --raw ${gud_data}/frame0.raw
                   COMMAND glint-sim render ${PROJECT_SOURCE_DIR}/sim/scenes/standard.toml --frame 1 --raw ${gud_data}/frame1.raw
                   DEPENDS glint-sim ${PROJECT_SOURCE_DIR}/sim/scenes/standard.toml
                   COMMENT "Two turntable frames of the standard scene for the GUD captures")
set(gud_files ${gud_data}/absent.umockdev ${gud_data}/absent.expect)
foreach(pair IN LISTS gud_cases)
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 case)
  list(APPEND gud_files ${gud_data}/${case}.umockdev ${gud_data}/${case}.pcap ${gud_data}/${case}.expect)
endforeach()
add_custom_command(OUTPUT ${gud_files}
                   COMMAND ${Python3_EXECUTABLE} ${gud_generator} --frames ${gud_data}/frame0.raw ${gud_data}/frame1.raw
                           --out ${gud_data} --sysfs ${gud_sysfs}
                   DEPENDS ${gud_data}/frame0.raw ${gud_data}/frame1.raw ${gud_generator} ${CMAKE_CURRENT_SOURCE_DIR}/usb_pcap.py
                   COMMENT "GUD device files and usbmon captures")
add_custom_target(gud_test_data DEPENDS ${gud_files})

add_executable(test_gud test_gud.cpp strict_main.cpp)
target_link_libraries(test_gud PRIVATE glint_host_usb GTest::gtest)  # own main()
glint_warnings(test_gud)
add_dependencies(test_gud gud_test_data)

# Outside umockdev: packing, bands and option checks.
add_test(NAME host.gud.pack COMMAND test_gud --gtest_filter=GudPack.*:GudBands.*:GudOptionsCheck.*)
# Under umockdev-run, one case each. TIMEOUT: a hang fails the test instead of stalling ctest (the slowest
# case waits out the 3000 ms bulk timeout on purpose).
foreach(pair IN LISTS gud_cases)
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 case)
  list(GET parts 1 test)
  add_test(NAME host.gud.${case}
           COMMAND ${GLINT_UMOCKDEV_RUN} -d ${gud_data}/${case}.umockdev -p ${gud_sysfs}=${gud_data}/${case}.pcap
                   -- $<TARGET_FILE:test_gud> --gtest_filter=GudReplay.${test})
  set_tests_properties(host.gud.${case} PROPERTIES TIMEOUT 30
                       ENVIRONMENT "GLINT_GUD_DATA=${gud_data};ASAN_OPTIONS=verify_asan_link_order=0")
endforeach()
add_test(NAME host.gud.absent
         COMMAND ${GLINT_UMOCKDEV_RUN} -d ${gud_data}/absent.umockdev -- $<TARGET_FILE:test_gud> --gtest_filter=GudReplay.Absent)
set_tests_properties(host.gud.absent PROPERTIES TIMEOUT 30
                     ENVIRONMENT "GLINT_GUD_DATA=${gud_data};ASAN_OPTIONS=verify_asan_link_order=0")

# ---- FT232H USB-to-SPI bridge (Ft232hBus): test_ft232h.cpp
# ft232h_gen.py computes, from each panel's traffic record (glint-sim render --stream), the USB transfers an
# FT232H bus must make with its own implementation of the MPSSE framing, and writes them as a usbmon capture
# plus the .umockdev device (usb_pcap.py). Under umockdev-run's pcap replay a transfer completes only if it
# matches the capture's next one. ft232h_decode.py turns a capture back into a record; on the panel emulator
# it must show glint-sim's glass PNG. Fault captures: -ENODEV mid-frame (unplug), the capture ending early
# (truncated) and one wrong byte (mismatch), with a 300 ms transfer timeout so they fail fast.
find_package(PNG REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(ft232h_data ${CMAKE_CURRENT_BINARY_DIR}/ft232h)
set(ft232h_scene ${PROJECT_SOURCE_DIR}/sim/scenes/standard.toml)
set(ft232h_gen ${CMAKE_CURRENT_SOURCE_DIR}/ft232h_gen.py)
set(ft232h_decode ${CMAKE_CURRENT_SOURCE_DIR}/ft232h_decode.py)
set(ft232h_sysfs /sys/devices/pci0000:00/0000:00:14.0/usb1/1-1)  # what usb_pcap.write_umockdev writes for 1:2
file(MAKE_DIRECTORY ${ft232h_data})
set(ft232h_files)
foreach(panel st7789_240x240 ssd1306_128x64)
  add_custom_command(OUTPUT ${ft232h_data}/${panel}.rec ${ft232h_data}/${panel}.png
                     COMMAND glint-sim render ${ft232h_scene} --panel ${panel} --stream ${ft232h_data}/${panel}.rec
                             -o ${ft232h_data}/${panel}.png
                     DEPENDS glint-sim ${ft232h_scene}
                     COMMENT "Recording the ${panel} driver's bus traffic and glass for the FT232H tests")
endforeach()
# name  record  generator arguments (the SSD1306 at its rated 10 MHz: divisor 2)
set(ft232h_cases
    "st7789_240x240|st7789_240x240|--clock,30000000"
    "st7789_240x240_joined|st7789_240x240|--clock,30000000,--join"
    "ssd1306_128x64|ssd1306_128x64|--clock,10000000"
    "unplug|st7789_240x240|--case,unplug,--timeout-ms,300"
    "truncated|st7789_240x240|--case,truncated,--timeout-ms,300"
    "mismatch|st7789_240x240|--case,mismatch,--timeout-ms,300")
foreach(entry IN LISTS ft232h_cases)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 rec)
  list(GET parts 2 gen_args)
  string(REPLACE "," ";" gen_args "${gen_args}")
  add_custom_command(OUTPUT ${ft232h_data}/${name}/dev.pcap ${ft232h_data}/${name}/dev.umockdev ${ft232h_data}/${name}/case.txt
                     COMMAND ${Python3_EXECUTABLE} ${ft232h_gen} --record ${ft232h_data}/${rec}.rec
                             --out ${ft232h_data}/${name} ${gen_args}
                     DEPENDS ${ft232h_data}/${rec}.rec ${ft232h_gen} ${CMAKE_CURRENT_SOURCE_DIR}/usb_pcap.py
                     COMMENT "FT232H capture: ${name}")
  list(APPEND ft232h_files ${ft232h_data}/${name}/dev.pcap)
endforeach()
add_custom_target(ft232h_test_data DEPENDS ${ft232h_files})

add_executable(test_ft232h test_ft232h.cpp strict_main.cpp)
target_link_libraries(test_ft232h PRIVATE glint_host_usb glint_panel PNG::PNG GTest::gtest)  # own main()
glint_warnings(test_ft232h)
add_dependencies(test_ft232h ft232h_test_data)

set(ft232h_skip "\\[  SKIPPED \\]")
# Outside umockdev: clock divisors, option checks, a VID:PID nobody has.
add_test(NAME host.ft232h.units COMMAND test_ft232h --gtest_filter=Ft232hClock.*:Ft232hOptionsCheck.*:Ft232hAbsent.*)
set_tests_properties(host.ft232h.units PROPERTIES SKIP_REGULAR_EXPRESSION "${ft232h_skip}")
# Under umockdev-run -p: one process per replay (a capture replays once).
function(ft232h_replay test name filter)
  add_test(NAME ${test}
           COMMAND ${GLINT_UMOCKDEV_RUN} -d ${ft232h_data}/${name}/dev.umockdev -p ${ft232h_sysfs}=${ft232h_data}/${name}/dev.pcap
                   -- $<TARGET_FILE:test_ft232h> --gtest_filter=${filter})
  set_tests_properties(${test} PROPERTIES TIMEOUT 60 SKIP_REGULAR_EXPRESSION "${ft232h_skip}"
                       ENVIRONMENT "GLINT_FT232H_CASE=${ft232h_data}/${name}/case.txt;ASAN_OPTIONS=verify_asan_link_order=0")
endfunction()
foreach(name st7789_240x240 st7789_240x240_joined ssd1306_128x64 unplug truncated mismatch)
  ft232h_replay(host.ft232h.replay.${name} ${name} Ft232hReplay.Capture)
endforeach()
foreach(name unplug mismatch)
  ft232h_replay(host.ft232h.broken.${name} ${name} Ft232hReplay.BrokenBusKeepsFailing)
endforeach()
ft232h_replay(host.ft232h.where ssd1306_128x64 Ft232hReplay.WhereSelectsTheDevice)
# The captures decoded (python) and shown on the emulator (C++): glint-sim's glass, pixel for pixel.
foreach(name st7789_240x240 st7789_240x240_joined ssd1306_128x64)
  string(REGEX REPLACE "_joined$" "" panel ${name})
  add_test(NAME host.ft232h.decode.${name}
           COMMAND ${Python3_EXECUTABLE} ${ft232h_decode} ${ft232h_data}/${name}/dev.pcap -o ${ft232h_data}/${name}/decoded.txt)
  set_tests_properties(host.ft232h.decode.${name} PROPERTIES FIXTURES_SETUP ft232h_decoded_${name})
  add_test(NAME host.ft232h.glass.${name} COMMAND test_ft232h --gtest_filter=Ft232hDecoded.*)
  set_tests_properties(host.ft232h.glass.${name} PROPERTIES FIXTURES_REQUIRED ft232h_decoded_${name}
                       SKIP_REGULAR_EXPRESSION "${ft232h_skip}"
                       ENVIRONMENT "GLINT_FT232H_DECODED=${ft232h_data}/${name}/decoded.txt;GLINT_FT232H_GLASS=${ft232h_data}/${panel}.png;GLINT_FT232H_PANEL=${panel}")
endforeach()

# ---- what streaming costs per frame on the spidev path (bytes, calls): the README's streaming table
add_executable(test_stream_costs test_stream_costs.cpp)
target_link_libraries(test_stream_costs PRIVATE glint_host_linux glint_panel GTest::gtest_main)
target_include_directories(test_stream_costs PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(test_stream_costs PRIVATE GLINT_SCENES="${PROJECT_SOURCE_DIR}/sim/scenes")
glint_warnings(test_stream_costs)
gtest_discover_tests(test_stream_costs TEST_PREFIX "host.stream_costs." DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "GLINT_REPORT_DIR=${GLINT_REPORT_DIR}")

# ---- glint-stream itself: a run into the emulator, --help, and the errors a user meets first (each must name
# what is wrong and exit non-zero).
set(expect ${PROJECT_SOURCE_DIR}/tests/cli/expect_run.cmake)
set(scene ${PROJECT_SOURCE_DIR}/sim/scenes/standard.toml)
function(stream_test name code pattern)
  string(REPLACE ";" "|" command "$<TARGET_FILE:glint-stream>;${ARGN}")
  add_test(NAME host.stream.${name} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command}" -DCODE=${code} "-DPATTERN=${pattern}" -P ${expect})
endfunction()
stream_test(emulator 0 "total: 8 frames: .* bytes/frame .* bus limit .* at 62.50 MHz" ${scene} -t emulator -p st7789_240x240 --spi-hz 62500000 -n 8)
stream_test(emulator_mono 0 "total: 4 frames" ${scene} -t emulator -p ssd1306_128x64 --dither bayer -n 4 --full)
set(every_option --transport --panel --rotation --shading --dither --device --gpiochip --dc --reset --backlight --spi-mode
    --max-transfer --usb-at --dc-pin --reset-pin --backlight-pin --spi-hz --frames --fps-limit --full --window-overhead --reconnect)
string(REPLACE ";" "&&" every_option "${every_option}")
stream_test(help 0 "${every_option}" --help)
stream_test(spidev_absent 1 "gpiochip-none: cannot open|/dev/spidev9.9" ${scene} -t spidev -p st7789_240x240 --device /dev/spidev9.9 --gpiochip gpiochip-none)
stream_test(ft232h_absent 1 "ft232h 0403:6014: not found" ${scene} -t ft232h -p st7789_240x240)
stream_test(gud_absent 1 "gud: no device 1d50:614d or 16d0:10a9 found" ${scene} -t gud)
stream_test(unknown_panel 2 "unknown panel \"st9999\"" ${scene} -t emulator -p st9999)
stream_test(no_panel 2 "--panel is required" ${scene} -t spidev)
stream_test(bad_scene 2 "does_not_exist.toml" ${PROJECT_SOURCE_DIR}/tests/data/bad/does_not_exist.toml -t emulator -p st7789_240x240)
