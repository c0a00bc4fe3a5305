#pragma once
/// A rectangular box in an object's local frame, as six faces wound outward (kept for
/// code that includes this header; the building blocks live in scene/shapes.hpp).
#include "scene/shapes.hpp"
