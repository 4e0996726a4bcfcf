#pragma once
// EXPECT_MESSAGE(text, "part", ...): the error message holds every part (file, JSON path,
// what is allowed), each reported separately when missing.

#include <gtest/gtest.h>

#include <string>

#define EXPECT_MESSAGE(message, ...)                                          \
  do {                                                                        \
    const std::string text = (message);                                       \
    for (const char* part : {__VA_ARGS__})                                    \
      EXPECT_NE(text.find(part), std::string::npos) << "in: " << text << "\n" \
                                                    << "missing: " << part;   \
  } while (0)
