# Warnings are errors on our own targets only; third-party headers come in as SYSTEM includes.
add_library(dm642_warnings INTERFACE)
target_compile_options(dm642_warnings INTERFACE -Wall -Wextra -Werror)

if(DM642_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

# dm642_target(NAME) applies the project's compile policy to one of our own targets.
function(dm642_target name)
    target_link_libraries(${name} PRIVATE dm642_warnings)
endfunction()
