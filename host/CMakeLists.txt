# host/ — streaming to real panels from Linux: spidev + libgpiod on single-board computers, and USB through
# libusb-1.0 (FT232H USB-to-SPI bridges, GUD displays). Every transport is a glint::host::HostBus, so the
# core's panel drivers run over any of them unchanged.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBGPIOD REQUIRED IMPORTED_TARGET libgpiod)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)

add_library(glint_host INTERFACE)
target_include_directories(glint_host INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(glint_host INTERFACE glint::core)

# glint_host_usb — libusb-1.0 transports: the shared UsbDevice helpers (usb.cpp) and the FT232H MPSSE SPI
# bridge (ft232h.cpp); other USB transports (GUD) add their sources with target_sources.
add_library(glint_host_usb STATIC src/usb.cpp src/ft232h.cpp)
target_link_libraries(glint_host_usb PUBLIC glint_host PkgConfig::LIBUSB)
glint_warnings(glint_host_usb)

# glint_host_linux — single-board computers: the spidev bus (spidev.cpp) and libgpiod control lines
# (gpiod_lines.cpp). libgpiod 2.x changed its API completely; the v2 implementation is compiled when
# pkg-config finds it (Debian 12 has 1.6.3, the one built and tested here).
add_library(glint_host_linux STATIC src/spidev.cpp src/gpiod_lines.cpp)
target_link_libraries(glint_host_linux PUBLIC glint_host PkgConfig::LIBGPIOD)
if(LIBGPIOD_VERSION VERSION_GREATER_EQUAL 2.0)
  target_compile_definitions(glint_host_linux PRIVATE GLINT_GPIOD_V2=1)
endif()
glint_warnings(glint_host_linux)

# GUD (Generic USB Display) displays over libusb: the protocol's host side (gud.cpp), in the same library
# as the other libusb transports.
target_sources(glint_host_usb PRIVATE src/gud.cpp)

# glint-stream: a scene turning, streamed to a panel over any transport (or into the panel emulator).
find_package(CLI11 CONFIG REQUIRED)
add_executable(glint-stream tools/glint_stream.cpp)
target_link_libraries(glint-stream PRIVATE glint_host_linux glint_host_usb glint_panel CLI11::CLI11)
glint_warnings(glint-stream)
