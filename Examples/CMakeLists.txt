# C++ and Python examples; each also runs as a test.
