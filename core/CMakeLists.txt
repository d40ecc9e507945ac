# The physics library: no I/O, no JSON. Public headers in include/grainstorm, the rest private.
file(GLOB core_sources CONFIGURE_DEPENDS src/*.cpp src/effects/*.cpp)
add_library(grainstorm_core STATIC ${core_sources})
target_include_directories(grainstorm_core PUBLIC include PRIVATE src)
target_link_libraries(grainstorm_core PRIVATE grainstorm_warnings)
# std::sqrt needs no errno check in the pair loop (nothing reads errno); results are unchanged.
target_compile_options(grainstorm_core PRIVATE -fno-math-errno)
