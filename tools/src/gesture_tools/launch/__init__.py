"""Both services as real processes on free loopback ports (`launched.launched_services`), for the
evaluation, the benchmarks and the end-to-end tests."""
