// What a call throws, as text: the message of the `Exception` that call() throws, or `if_none`
// when it returns (another exception goes on to fail the test).
#pragma once

#include <string>
#include <utility>

namespace lifeline::testing {

template <class Exception, class Call>
std::string message_of(Call&& call, const std::string& if_none) {
  try {
    std::forward<Call>(call)();
  } catch (const Exception& e) {
    return e.what();
  }
  return if_none;
}

}  // namespace lifeline::testing
