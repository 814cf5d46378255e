// A SQLite VFS for power-cut tests, the way SQLite tests itself (its test_vfs.c and
// test_journal.c keep unsynced data aside and drop it on a simulated crash): it wraps the
// default unix VFS, keeps every write to a named file in memory until that file is synced, and
// on a simulated power cut drops every write not yet synced. Registered in-process with
// sqlite3_vfs_register (an LD_PRELOAD shim could not be loaded by the sanitized suite).
//
// The model of the disk: a file's durable content is what the real file holds; a write or a
// truncate is a pending operation of that file (all handles of one path share them, so two
// connections, such as the store's writer and its checkpointer, read what each other wrote); a
// sync of any handle writes that file's pending operations to the real file in order. A power
// cut (the armed countdown of write, truncate and sync calls reaching zero, or Cut()) drops
// every pending operation of every file, and from then on until PowerOn() every write, truncate,
// sync and delete fails with SQLITE_IOERR, as nothing runs after a power cut. Not modelled: the
// directory (a created or deleted file is so at once), torn sectors within one write, and the
// shared-memory index (-shm), which SQLite rebuilds from the log when it is opened again.
#pragma once

#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <map>
#include <mutex>
#include <new>
#include <string>
#include <vector>

namespace srblab::server::testing {

class PowerCutVfs {
 public:
  // Registers the VFS as SQLite's default (every sqlite3_open without a VFS name uses it).
  PowerCutVfs() {
    real_ = sqlite3_vfs_find(nullptr);
    vfs_ = *real_;
    vfs_.szOsFile = static_cast<int>(sizeof(File));
    vfs_.zName = "srblab-power-cut";
    vfs_.pAppData = this;
    vfs_.xOpen = &Open;
    vfs_.xDelete = &Delete;
    sqlite3_vfs_register(&vfs_, 1);
  }
  // Unregisters it; the unix VFS is the default again. Every connection must be closed.
  ~PowerCutVfs() {
    sqlite3_vfs_unregister(&vfs_);
    sqlite3_vfs_register(real_, 1);
  }
  PowerCutVfs(const PowerCutVfs&) = delete;
  PowerCutVfs& operator=(const PowerCutVfs&) = delete;

  // The power fails at the `calls`-th write, truncate or sync from now (that call is lost).
  void ArmCut(int64_t calls) {
    std::lock_guard lock(mutex_);
    countdown_ = calls;
  }
  // The power fails now.
  void Cut() {
    std::lock_guard lock(mutex_);
    CutLocked();
  }
  bool cut() const { return off_; }
  // Power back: the disk holds what was synced before the cut.
  void PowerOn() {
    std::lock_guard lock(mutex_);
    off_ = false;
    countdown_ = -1;
  }
  // Forgets every file (after the test removed them behind SQLite's back).
  void Forget() {
    std::lock_guard lock(mutex_);
    files_.clear();
  }
  // Syncs that reached the disk for files whose name ends with `suffix` ("-wal", ".db").
  int64_t SyncsOf(const std::string& suffix) {
    std::lock_guard lock(mutex_);
    int64_t n = 0;
    for (const auto& [path, state] : files_) {
      if (path.size() >= suffix.size() &&
          path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) {
        n += state.syncs;
      }
    }
    return n;
  }

 private:
  struct Op {
    int64_t offset;         // a write's offset, or a truncate's new size
    std::string bytes;      // a write's bytes
    bool truncate = false;  // true: truncate to `offset`
  };
  struct FileState {
    std::vector<Op> pending;  // in order, not yet on the real file
    int64_t syncs = 0;
  };
  struct File {
    sqlite3_file base;
    sqlite3_file* real;
    PowerCutVfs* vfs;
    std::string path;  // "" for a temporary file: passed through, never lost
  };

  static File* Of(sqlite3_file* f) { return reinterpret_cast<File*>(f); }

  // Counts a call toward an armed cut; false if the power is (now) off.
  bool PowerLocked() {
    if (off_) return false;
    if (countdown_ > 0 && --countdown_ == 0) {
      CutLocked();
      return false;
    }
    return true;
  }
  void CutLocked() {
    for (auto& [path, state] : files_) state.pending.clear();
    off_ = true;
    countdown_ = -1;
  }

  // The real file's size with the pending operations applied.
  static int64_t LogicalSize(sqlite3_file* real, const FileState& state) {
    sqlite3_int64 size = 0;
    real->pMethods->xFileSize(real, &size);
    int64_t s = size;
    for (const Op& op : state.pending) {
      s = op.truncate ? op.offset : std::max<int64_t>(s, op.offset + int64_t(op.bytes.size()));
    }
    return s;
  }

  static int Open(sqlite3_vfs* vfs, const char* name, sqlite3_file* file, int flags,
                  int* out_flags) {
    auto* self = static_cast<PowerCutVfs*>(vfs->pAppData);
    File* f = Of(file);
    f->base.pMethods = nullptr;
    f->real = static_cast<sqlite3_file*>(sqlite3_malloc(self->real_->szOsFile));
    if (!f->real) return SQLITE_NOMEM;
    std::memset(f->real, 0, static_cast<std::size_t>(self->real_->szOsFile));
    const int rc = self->real_->xOpen(self->real_, name, f->real, flags, out_flags);
    if (rc != SQLITE_OK) {
      if (f->real->pMethods) f->real->pMethods->xClose(f->real);
      sqlite3_free(f->real);
      f->real = nullptr;
      return rc;
    }
    new (&f->path) std::string(name ? name : "");
    f->vfs = self;
    f->base.pMethods = &kMethods;
    if (!f->path.empty()) {
      std::lock_guard lock(self->mutex_);
      self->files_[f->path];  // a created file exists at once (the directory is not modelled)
    }
    return SQLITE_OK;
  }

  static int Delete(sqlite3_vfs* vfs, const char* name, int sync_dir) {
    auto* self = static_cast<PowerCutVfs*>(vfs->pAppData);
    std::lock_guard lock(self->mutex_);
    if (!self->PowerLocked()) return SQLITE_IOERR_DELETE;
    self->files_.erase(name);
    return self->real_->xDelete(self->real_, name, sync_dir);
  }

  static int Close(sqlite3_file* file) {
    File* f = Of(file);
    const int rc = f->real->pMethods->xClose(f->real);
    sqlite3_free(f->real);
    f->path.~basic_string();
    return rc;
  }

  static int Read(sqlite3_file* file, void* buffer, int amount, sqlite3_int64 offset) {
    File* f = Of(file);
    if (f->path.empty()) return f->real->pMethods->xRead(f->real, buffer, amount, offset);
    std::lock_guard lock(f->vfs->mutex_);
    const FileState& state = f->vfs->files_[f->path];
    int rc = f->real->pMethods->xRead(f->real, buffer, amount, offset);  // zero-fills if short
    if (rc != SQLITE_OK && rc != SQLITE_IOERR_SHORT_READ) return rc;
    if (state.pending.empty()) return rc;
    auto* out = static_cast<char*>(buffer);
    const int64_t begin = offset, end = offset + amount;
    for (const Op& op : state.pending) {
      if (op.truncate) {
        if (op.offset < end) {
          const int64_t from = std::max(begin, op.offset);
          std::memset(out + (from - begin), 0, static_cast<std::size_t>(end - from));
        }
        continue;
      }
      const int64_t from = std::max(begin, op.offset);
      const int64_t to = std::min(end, op.offset + int64_t(op.bytes.size()));
      if (from < to) {
        std::memcpy(out + (from - begin), op.bytes.data() + (from - op.offset),
                    static_cast<std::size_t>(to - from));
      }
    }
    const int64_t size = LogicalSize(f->real, state);
    if (size >= end) return SQLITE_OK;
    const int64_t valid = std::max(begin, size);
    std::memset(out + (valid - begin), 0, static_cast<std::size_t>(end - valid));
    return SQLITE_IOERR_SHORT_READ;
  }

  static int Write(sqlite3_file* file, const void* buffer, int amount, sqlite3_int64 offset) {
    File* f = Of(file);
    if (f->path.empty()) return f->real->pMethods->xWrite(f->real, buffer, amount, offset);
    std::lock_guard lock(f->vfs->mutex_);
    if (!f->vfs->PowerLocked()) return SQLITE_IOERR_WRITE;
    f->vfs->files_[f->path].pending.push_back(Op{
        offset, std::string(static_cast<const char*>(buffer), static_cast<std::size_t>(amount))});
    return SQLITE_OK;
  }

  static int Truncate(sqlite3_file* file, sqlite3_int64 size) {
    File* f = Of(file);
    if (f->path.empty()) return f->real->pMethods->xTruncate(f->real, size);
    std::lock_guard lock(f->vfs->mutex_);
    if (!f->vfs->PowerLocked()) return SQLITE_IOERR_TRUNCATE;
    f->vfs->files_[f->path].pending.push_back(Op{size, {}, true});
    return SQLITE_OK;
  }

  // Writes the file's pending operations to the real file: they are on disk now. (The real
  // fsync is left out: only the model's disk matters to the tests, and it keeps them fast.)
  static int Sync(sqlite3_file* file, int flags) {
    File* f = Of(file);
    if (f->path.empty()) return f->real->pMethods->xSync(f->real, flags);
    std::lock_guard lock(f->vfs->mutex_);
    if (!f->vfs->PowerLocked()) return SQLITE_IOERR_FSYNC;
    FileState& state = f->vfs->files_[f->path];
    for (const Op& op : state.pending) {
      const int rc = op.truncate
                         ? f->real->pMethods->xTruncate(f->real, op.offset)
                         : f->real->pMethods->xWrite(f->real, op.bytes.data(),
                                                     static_cast<int>(op.bytes.size()), op.offset);
      if (rc != SQLITE_OK) return rc;
    }
    state.pending.clear();
    ++state.syncs;
    return SQLITE_OK;
  }

  static int FileSize(sqlite3_file* file, sqlite3_int64* size) {
    File* f = Of(file);
    if (f->path.empty()) return f->real->pMethods->xFileSize(f->real, size);
    std::lock_guard lock(f->vfs->mutex_);
    *size = LogicalSize(f->real, f->vfs->files_[f->path]);
    return SQLITE_OK;
  }

  static int FileControl(sqlite3_file* file, int op, void* arg) {
    File* f = Of(file);
    // The unix VFS would grow the real file itself for these, behind the pending writes.
    if (!f->path.empty() && (op == SQLITE_FCNTL_SIZE_HINT || op == SQLITE_FCNTL_CHUNK_SIZE)) {
      return SQLITE_OK;
    }
    return f->real->pMethods->xFileControl(f->real, op, arg);
  }

  // Locks and the shared-memory index go to the real file.
  static int Lock(sqlite3_file* f, int level) {
    return Of(f)->real->pMethods->xLock(Of(f)->real, level);
  }
  static int Unlock(sqlite3_file* f, int level) {
    return Of(f)->real->pMethods->xUnlock(Of(f)->real, level);
  }
  static int CheckReservedLock(sqlite3_file* f, int* out) {
    return Of(f)->real->pMethods->xCheckReservedLock(Of(f)->real, out);
  }
  static int SectorSize(sqlite3_file* f) { return Of(f)->real->pMethods->xSectorSize(Of(f)->real); }
  static int DeviceCharacteristics(sqlite3_file* f) {
    return Of(f)->real->pMethods->xDeviceCharacteristics(Of(f)->real);
  }
  static int ShmMap(sqlite3_file* f, int region, int size, int extend, void volatile** out) {
    return Of(f)->real->pMethods->xShmMap(Of(f)->real, region, size, extend, out);
  }
  static int ShmLock(sqlite3_file* f, int offset, int n, int flags) {
    return Of(f)->real->pMethods->xShmLock(Of(f)->real, offset, n, flags);
  }
  static void ShmBarrier(sqlite3_file* f) { Of(f)->real->pMethods->xShmBarrier(Of(f)->real); }
  static int ShmUnmap(sqlite3_file* f, int delete_flag) {
    return Of(f)->real->pMethods->xShmUnmap(Of(f)->real, delete_flag);
  }

  // Version 2: no xFetch, so SQLite never maps a file and reads every page through Read.
  static constexpr sqlite3_io_methods kMethods = {2,
                                                  &Close,
                                                  &Read,
                                                  &Write,
                                                  &Truncate,
                                                  &Sync,
                                                  &FileSize,
                                                  &Lock,
                                                  &Unlock,
                                                  &CheckReservedLock,
                                                  &FileControl,
                                                  &SectorSize,
                                                  &DeviceCharacteristics,
                                                  &ShmMap,
                                                  &ShmLock,
                                                  &ShmBarrier,
                                                  &ShmUnmap,
                                                  nullptr,
                                                  nullptr};

  sqlite3_vfs* real_ = nullptr;
  sqlite3_vfs vfs_{};
  std::mutex mutex_;
  std::map<std::string, FileState> files_;
  int64_t countdown_ = -1;
  std::atomic<bool> off_{false};
};

}  // namespace srblab::server::testing
