# Benchmarks: programs that print measured numbers (never run as tests).
add_executable(bench_exchange exchange.cpp)
target_link_libraries(bench_exchange PRIVATE cfddem_driver)
