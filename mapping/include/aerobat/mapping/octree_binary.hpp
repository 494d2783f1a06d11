#pragma once
/// \file octree_binary.hpp
/// The OctoMap binary format (map.bt) written to any stream, quietly.

#include <iosfwd>

namespace octomap {
class OcTree;
}  // namespace octomap

namespace aerobat::mapping {

/// Write `tree` to `out` as an OctoMap binary file, the bytes `writeBinaryConst` writes, without
/// its progress print on stderr (Debian's liboctomap is built with its debug output on). Like
/// writeBinaryConst it writes the tree as it is: call toMaxLikelihood() and prune() first for
/// what `writeBinary` would write. Returns false when the stream failed.
bool writeOcTreeBinary(const octomap::OcTree& tree, std::ostream& out);

}  // namespace aerobat::mapping
