# LLVM's lld links our executables about four times faster than GNU ld (dm642tb under the
# asan preset: 5.6 s with ld.bfd, 3.5 s with gold, 1.4 s with lld), and a build links ~80
# executables (tests, dm642tb, benchmarks), so the linker is a real share of CI's build time
# (docs/reliability.md).
# The output is the same program; a toolchain without lld links with its default linker.
option(DM642_USE_LLD "Link with lld when the toolchain accepts -fuse-ld=lld" ON)
if(DM642_USE_LLD)
    include(CheckLinkerFlag)
    check_linker_flag(CXX "-fuse-ld=lld" DM642_LLD_WORKS)
    if(DM642_LLD_WORKS)
        add_link_options(-fuse-ld=lld)
    else()
        message(STATUS "lld not found: linking with the default linker (tb/scripts/setup.sh "
                       "installs lld)")
    endif()
endif()
