ebug_gtest(core_tests
  SOURCES
    angle_test.cpp
    params_test.cpp
    observation_test.cpp
  LIBS ebug_core)
