# kerf_target_defaults(<target> [C|CXX])
# One place for what every kerf target gets: warnings (as errors when kerf is
# the top-level project), hidden visibility, fp-contract off so golden
# floats do not depend on FMA contraction, and the optional sanitizers.
function(kerf_target_defaults target)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE
      -Wall -Wextra -Wpedantic -Wshadow -Wundef -Wcast-align -Wwrite-strings
      $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes -Wmissing-prototypes -Wold-style-definition>
      -ffp-contract=off)
    if(KERF_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
  set_target_properties(${target} PROPERTIES
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(KERF_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${KERF_SANITIZE} -fno-omit-frame-pointer
                           -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${KERF_SANITIZE})
  endif()
endfunction()
