# The project's own code builds warning-free; dependencies are included as SYSTEM.
# Two GCC 12 warnings are known false positives inside libstdc++ and stay warnings, not
# errors: -Wmaybe-uninitialized for std::variant members holding std::optional (plan steps
# pushed into a vector), and -Wrestrict for std::string concatenation at -O3 (GCC bug 105329).
function(passplan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-restrict>)
endfunction()
