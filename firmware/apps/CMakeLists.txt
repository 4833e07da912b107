# firmware/apps — applications on the boards of firmware/boards/, each built for every board (or the one
# board) whose core matches this cross build's GLINT_CPU.
#
#   runtime_check_<board>   the shared startup's promises (.data, .bss, constructors, semihosting), any board

foreach(board lm3s6965evb microbit)
  glint_board_fits(${board} fits)
  if(fits)
    glint_board_image(TARGET runtime_check_${board} BOARD ${board} SOURCES runtime_check.cpp)
  endif()
endforeach()
