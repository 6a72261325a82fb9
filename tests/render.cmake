# Renderer tests (sim/render).
rearrange_add_test(render_test render_test.cpp)
find_package(GIF REQUIRED)
target_link_libraries(render_test PRIVATE rearrange::render GIF::GIF)
add_test(NAME build_check_no_libgl_with_osmesa
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_no_libgl.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
# the interactive replay in headless Chromium (issue 17); skipped without chromium
rearrange_add_test(replay_browser_test replay_browser_test.cpp)
target_link_libraries(replay_browser_test PRIVATE rearrange::render rearrange::sim rearrange::robots)
rearrange_add_test(gl_backend_test gl_backend_test.cpp)
target_link_libraries(gl_backend_test PRIVATE rearrange::render)
