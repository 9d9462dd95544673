# The common layer (common/): number text, exact seconds, XML text. (The headers beside this
# file are the tests' own helpers, on every test's include path.)
lifeline_add_test(common_test SOURCES common_test.cpp LIBRARIES lifeline_common)
