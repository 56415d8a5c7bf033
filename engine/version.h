#pragma once

namespace fulcrum {
inline constexpr const char* kVersion = "0.1.0";
}
