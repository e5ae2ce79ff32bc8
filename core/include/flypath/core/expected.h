#pragma once
// A small value-or-error type: errors at the edges (files, JSON, glTF, command line) travel
// as values so no exception crosses a module boundary.
#include <string>
#include <utility>
#include <variant>

namespace flypath {

// What went wrong, already phrased for the user: "FILE: what is wrong (which element)".
// `kind` separates bad input (exit code 2) from runtime failure (exit code 1).
struct Error {
    enum class Kind { BadInput, Runtime };
    std::string message;
    Kind kind = Kind::BadInput;

    static Error badInput(std::string text) { return {std::move(text), Kind::BadInput}; }
    static Error runtime(std::string text) { return {std::move(text), Kind::Runtime}; }
};

template <class T>
class [[nodiscard]] Expected {
public:
    Expected(T value) : state_(std::move(value)) {}
    Expected(Error error) : state_(std::move(error)) {}

    bool ok() const { return state_.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<0>(state_); }
    const T& value() const& { return std::get<0>(state_); }
    T&& value() && { return std::get<0>(std::move(state_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const { return std::get<1>(state_); }

private:
    std::variant<T, Error> state_;
};

// Success or an error, for operations that produce nothing.
class [[nodiscard]] Status {
public:
    Status() = default;
    Status(Error error) : error_(std::move(error)), failed_(true) {}
    static Status success() { return {}; }

    bool ok() const { return !failed_; }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return error_; }

private:
    Error error_;
    bool failed_ = false;
};

}  // namespace flypath
