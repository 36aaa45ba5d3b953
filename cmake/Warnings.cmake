# The project's own code builds warning-free; dependencies are included as SYSTEM.
# GCC 12 reports -Wmaybe-uninitialized falsely for std::variant members holding
# std::optional (plan steps pushed into a vector), so that one warning is not an error.
function(passplan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror
    $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized -Wno-maybe-uninitialized>)
endfunction()
