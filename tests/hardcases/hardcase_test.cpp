// One test per case of cases/ with this binary's label (HARDCASE_LABEL): see hardcase_runner.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "hardcase_runner.hpp"

namespace grainstorm::hardcase {
namespace {

class HardCase : public testing::TestWithParam<std::filesystem::path> {};

TEST_P(HardCase, MeetsItsExpectations) {
  run_case(GetParam());
}

// gtest names allow only letters, digits and underscores.
std::string case_name(const testing::TestParamInfo<std::filesystem::path>& param) {
  std::string name = param.param.stem().string();
  std::replace_if(
      name.begin(), name.end(), [](unsigned char c) { return !std::isalnum(c); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Cases, HardCase, testing::ValuesIn(cases_with_label(HARDCASE_LABEL)),
                         case_name);

}  // namespace
}  // namespace grainstorm::hardcase
