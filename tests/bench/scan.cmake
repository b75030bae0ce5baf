# Scan layer: sweep and basin throughput on 1 and 2 threads, warm against cold cycle starts.
hybridgait_add_benchmark(scan_bench SOURCES scan_bench.cc
  LIBS hybridgait::scan hybridgait::cycles hybridgait::models)
