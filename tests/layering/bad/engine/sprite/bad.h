// Breaks two layering rules on purpose: tests/layering/layering_test.cmake must refuse this tree.
#pragma once
#include "engine/gpu/context.h"
#include "prerender/prerender.h"
