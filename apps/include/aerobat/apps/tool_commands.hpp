#pragma once
/// \file tool_commands.hpp
/// `aerobat render` and `aerobat trim`: one-shot tools around the simulator.

#include "aerobat/apps/cli.hpp"

namespace aerobat::apps {

/// Writes left.png, right.png, depth.png (mm, 16-bit), disparity.png (8-bit view) and
/// disparity.tiff (float px). Returns the exit code.
int renderCommand(const RenderArgs& args);

/// Prints the level-flight trim of an airframe. Exit code 1 when no trim exists.
int trimCommand(const TrimArgs& args);

}  // namespace aerobat::apps
