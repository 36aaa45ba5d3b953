# The project's own code builds warning-free; dependencies are included as SYSTEM.
function(passplan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()
