// An error that names what is wrong: the call throws an E whose message holds `part`.
// (EXPECT_THROW passes on any error of the type, whatever it says.)
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <string>

template <class E = std::exception, class Call>
void expect_error(Call&& call, const std::string& part) {
  try {
    call();
    ADD_FAILURE() << "no exception; expected one saying '" << part << "'";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "wanted '" << part << "' in: " << e.what();
  }
}
