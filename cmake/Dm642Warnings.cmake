# Warnings are errors on our own targets only; third-party headers come in as SYSTEM includes.
add_library(dm642_warnings INTERFACE)
target_compile_options(dm642_warnings INTERFACE -Wall -Wextra -Werror)

# GCC links the sanitizer runtimes with --no-as-needed, and from there on every library on the
# command line became a dependency: a model test that uses none of OpenCV's imgcodecs still
# loaded its GDAL chain, 147 shared objects and 0.44 s per start under ASan instead of 9 and
# 0.10 s. --as-needed restores what the release build gets, for every one of the suite's
# ~700 test processes (docs/reliability.md).
if(DM642_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined LINKER:--as-needed)
endif()

# Fuzz builds (tb/scripts/fuzz.sh, clang only): every object gets libFuzzer's coverage
# instrumentation and the sanitizers, so findings inside the parsers are seen; only the fuzz_*
# executables link libFuzzer's main.
if(DM642_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

# dm642_target(NAME) applies the project's compile policy to one of our own targets.
function(dm642_target name)
    target_link_libraries(${name} PRIVATE dm642_warnings)
endfunction()
