#pragma once
/// \file What every FuseLab fuzz harness shares: bad input must end as fuselab::InputError; any other
/// exception escaping a parser is a bug (it would print a message without file and line), so it aborts
/// and libFuzzer keeps the input.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "core/error.h"

namespace fuselab::fuzz {

/// Runs `f`; InputError is the accepted way to reject an input, anything else aborts.
template <class F>
void expect_input_error_only(F&& f) {
  try {
    f();
  } catch (const fuselab::InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: a non-InputError exception escaped: %s\n", e.what());
    std::abort();
  }
}

}  // namespace fuselab::fuzz
