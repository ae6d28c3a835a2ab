# Benchmarks print figures; they are not tests. Run them with scripts/bench.sh.
find_package(benchmark QUIET)
# The benchmarks read ../shared/data beside the source tree.
add_compile_definitions(HUECAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
huecap_bench(bench_gltf huecap_exporters huecap_io)
huecap_bench(bench_solve huecap_solve huecap_io)
huecap_bench(bench_c3d huecap_exporters huecap_io)
huecap_bench(bench_text_io huecap_exporters huecap_io)
huecap_bench(bench_frontend huecap_capture)
huecap_bench(bench_track huecap_capture)
huecap_bench(bench_render huecap_render)
# Runs the huecap executable and ffmpeg: whole-process capture time against the decode bound.
huecap_bench(bench_capture_video)
target_compile_definitions(huecap_bench_capture_video PRIVATE HUECAP_EXE="$<TARGET_FILE:huecap>")
add_dependencies(huecap_bench_capture_video huecap)
