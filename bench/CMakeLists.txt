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
huecap_bench(bench_render huecap_synth)
