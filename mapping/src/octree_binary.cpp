#include "aerobat/mapping/octree_binary.hpp"

#include <ostream>

#include <octomap/OcTree.h>

namespace aerobat::mapping {

bool writeOcTreeBinary(const octomap::OcTree& tree, std::ostream& out) {
  // The header of AbstractOccupancyOcTree::writeBinaryConst (octomap 1.9), byte for byte.
  out << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n";
  out << "id " << tree.getTreeType() << std::endl;
  out << "size " << tree.size() << std::endl;
  out << "res " << tree.getResolution() << std::endl;
  out << "data" << std::endl;
  tree.writeBinaryData(out);
  return out.good();
}

}  // namespace aerobat::mapping
