# Benchmarks compare each hot stage with a peer side by side in one run; they are not tests.
