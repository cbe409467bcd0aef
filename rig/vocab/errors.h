#pragma once
//! \file Error types shared by every oris module.
//!
//! Bad input (a file, a field, a value) throws InvalidInput or IoError with a message that names
//! the file and the field: `rig.json: muscles[3].clamp: expected [min, max] with min <= max`.
//! Libraries never print and never exit; the front end prints the message chain.

#include <stdexcept>
#include <string>

namespace oris {

//! Input that is well-formed as a file but wrong in content (unknown name, value out of range).
class InvalidInput : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

//! A file that cannot be read, written or parsed.
class IoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

//! Internal invariant broken at an entry point (a bug, not bad input).
#define ORIS_CHECK(cond, msg)                                                          \
    do {                                                                               \
        if (!(cond)) throw std::logic_error(std::string("oris internal check: ") + (msg)); \
    } while (0)

}  // namespace oris
