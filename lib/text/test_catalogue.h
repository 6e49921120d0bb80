#pragma once

// The catalogue the text tests use: the names of data/expressions.toml, 5 degrees each.

#include "text/parser.h"

namespace faceanim::text::testing {

inline ExpressionCatalogue testCatalogue() {
  return {{"SMILE", 5},   {"EYEBROW", 5}, {"HAPPINESS", 5}, {"SADNESS", 5},
          {"ANGER", 5},   {"FEAR", 5},    {"SURPRISE", 5},  {"DISGUST", 5}};
}

}  // namespace faceanim::text::testing
