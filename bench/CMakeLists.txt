# Benchmarks arrive in the next commit.
