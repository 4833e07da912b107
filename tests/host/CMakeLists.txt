# tests/host — the Linux and USB transports (host/) with the real libraries against emulated devices:
# umockdev's spidev emulation and USB pcap replay (TESTRIGS §4), a recording GPIO implementation for the
# control lines, and the panel emulators of sim/ for what the bytes show.
find_program(GLINT_UMOCKDEV_RUN umockdev-run)
if(NOT GLINT_UMOCKDEV_RUN)
  message(FATAL_ERROR "tests/host needs umockdev-run (Debian: apt-get install umockdev, or .ci/install-deps)")
endif()
