// Footprints and meshes (see geodata_test.cpp for the elevation models).
#include <catch2/catch.hpp>

#include "../test_util.hpp"
#include "scene/scene.hpp"

using namespace aeoss;
using namespace aeoss::test;
