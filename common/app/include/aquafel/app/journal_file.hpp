#pragma once
/// The roles' durable journal on disk: an append-only file of records, each framed as
/// [u32 length][u32 CRC-32][bytes] and fsync'ed before append() returns. On open, the records
/// are read back; a torn or corrupt tail (a crash inside a write) is cut off.
///
/// Why not SQLite: the journal is only ever appended and replayed whole, by one process; a frame
/// with a checksum and one fsync per record is all the durability it needs, with no schema.
#include <string>
#include <vector>

#include "aquafel/core/role.hpp"

namespace aquafel::app {

class FileJournal : public Journal {
 public:
  /// Opens (creating) `path`; throws std::runtime_error naming it when it cannot.
  explicit FileJournal(std::string path);
  ~FileJournal() override;
  FileJournal(const FileJournal&) = delete;
  FileJournal& operator=(const FileJournal&) = delete;

  void append(const std::string& record) override;
  void append_unsynced(const std::string& record) override;
  std::vector<std::string> records() const override { return records_; }
  /// Bytes cut off a torn tail at open (0 for a clean file).
  long torn_bytes() const { return torn_; }
  /// Removes the file (the mission is over: nothing to resume).
  void remove();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::vector<std::string> records_;
  long torn_ = 0;
};

}  // namespace aquafel::app
