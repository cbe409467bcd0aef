#pragma once
// The message of the exception a call throws, for tests of error messages.

#include <exception>
#include <functional>
#include <string>

namespace oris::test {

//! e.what() of what `f` throws; "(no exception)" when it returns.
inline std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no exception)";
}

}  // namespace oris::test
