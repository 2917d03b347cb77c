#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <filesystem>

#include "admm_test_util.hpp"

std::string splitmpc::test::outputDir() {
  const std::string dir = SPLITMPC_ADMM_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  return dir;
}
