# Warnings for glint's own targets: on, and fatal. Third-party headers come in as SYSTEM and stay quiet.
set(GLINT_WARNINGS
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast
    -Wnon-virtual-dtor -Wcast-align -Wdouble-promotion -Werror)

function(glint_warnings target)
  target_compile_options(${target} PRIVATE ${GLINT_WARNINGS})
endfunction()
