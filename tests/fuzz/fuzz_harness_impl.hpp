#pragma once
// Template part of fuzz_harness.hpp.

#include <exception>
#include <new>
#include <typeinfo>

#include "teleassist/core/error.hpp"

namespace teleassist::fuzz {

template <class Read>
void ExpectReadOrRefuse(std::string_view target, Read&& read) {
  try {
    read();
  } catch (const core::Error& e) {
    // bad data or a missing input: the refusal a user should get
    if (e.code() == core::ExitCode::kDataError || e.code() == core::ExitCode::kNoInput) return;
    Violation(target, std::string("exit ") + std::to_string(static_cast<int>(e.code())) + ": " +
                          e.what());
  } catch (const std::bad_alloc&) {
    Violation(target, "std::bad_alloc (an input made the reader allocate without bound)");
  } catch (const std::exception& e) {
    Violation(target, std::string("unexpected ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    Violation(target, "an exception that is not a std::exception");
  }
}

}  // namespace teleassist::fuzz
