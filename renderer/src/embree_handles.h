#pragma once
// RAII handles for Embree objects: copy retains, move steals, destructor releases.
#include <embree3/rtcore.h>

#include <string>
#include <utility>

namespace flypath::embree {

template <class Handle, void (*Retain)(Handle), void (*Release)(Handle)>
class Ref {
public:
    Ref() = default;
    explicit Ref(Handle handle) : handle_(handle) {}  // adopts a new handle (no retain)
    Ref(const Ref& other) : handle_(other.handle_) {
        if (handle_) Retain(handle_);
    }
    Ref(Ref&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
    Ref& operator=(Ref other) noexcept {
        std::swap(handle_, other.handle_);
        return *this;
    }
    ~Ref() {
        if (handle_) Release(handle_);
    }
    Handle get() const { return handle_; }
    explicit operator bool() const { return handle_ != nullptr; }

private:
    Handle handle_ = nullptr;
};

using Device = Ref<RTCDevice, rtcRetainDevice, rtcReleaseDevice>;
using Scene = Ref<RTCScene, rtcRetainScene, rtcReleaseScene>;
using Geometry = Ref<RTCGeometry, rtcRetainGeometry, rtcReleaseGeometry>;

// Errors reported by Embree's callback, which must not throw: the callback records the first
// error here and the caller checks it after each Embree call that can fail.
struct ErrorSink {
    RTCError code = RTC_ERROR_NONE;
    std::string message;
};

inline void recordError(void* userPtr, RTCError code, const char* text) noexcept {
    auto* sink = static_cast<ErrorSink*>(userPtr);
    if (sink->code == RTC_ERROR_NONE) {
        sink->code = code;
        try {
            sink->message = text ? text : "unknown Embree error";
        } catch (...) {
        }
    }
}

}  // namespace flypath::embree
