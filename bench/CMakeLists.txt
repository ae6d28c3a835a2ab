# Benchmarks print figures; they are not tests. Run them with scripts/bench.sh.
find_package(benchmark QUIET)
huecap_bench(bench_gltf huecap_exporters huecap_io)
