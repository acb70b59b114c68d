// OutputDir: all-or-nothing writing of an output folder.
//
// OutputDir(out)  checks that OUT can be made (OUT is not a file, its parent is writable;
//                 missing parent folders are made) and creates a private staging folder
//                 beside it; throws MeshError "OUT: problem" otherwise, before any work.
// path(name)      where to write `name` in the staging folder.
// discard()       drops what was staged and the parent folders it made, leaving OUT as it
//                 was.
// commit()        moves every staged entry into OUT (created if needed), replacing the
//                 entries of the same name; the staging folder is removed.
// The destructor removes the staging folder if commit() was never reached, so a failed
// run leaves OUT as it was.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace meshseq {

class OutputDir {
 public:
  explicit OutputDir(const std::string& out);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  std::string path(const std::string& name) const;
  void commit();
  void discard();  // removes the staging folder now (what the destructor does)

 private:
  void remove_created();
  std::filesystem::path out_, stage_;
  std::vector<std::filesystem::path> created_;  // parent folders this made
  bool committed_ = false;
};

}  // namespace meshseq
