// expand_inputs: the mesh files of a sequence, in frame order.
//
// Input   the INPUT arguments: mesh files (taken in the order given), directories (their
//         .obj/.off/.ply files in natural order: frame2 before frame10) or glob patterns
//         (their matches in natural order).
// Output  the list of paths. Throws MeshError "ARG: problem" for an argument that names
//         nothing, a directory with no mesh file, or a pattern that matches no file.
#pragma once
#include <string>
#include <vector>

namespace meshseq {

std::vector<std::string> expand_inputs(const std::vector<std::string>& args);

// a < b in natural order: runs of digits compare as numbers.
bool natural_less(const std::string& a, const std::string& b);

}  // namespace meshseq
