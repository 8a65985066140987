# Options every vantage target shares: warnings, warnings-as-errors (CI), sanitizers.
# Applied per target (no global flags) through vantage_target_options().

function(vantage_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # -Wshadow: a local hiding a member or an outer local (issue 13); -Wall -Wextra do not cover it.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(VANTAGE_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(VANTAGE_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                                             -fno-sanitize-recover=undefined
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(VANTAGE_TSAN)
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=thread)
  endif()
endfunction()
