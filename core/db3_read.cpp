#include "core/db3_read.hpp"

#include <sqlite3.h>

#include "core/error.hpp"

namespace magnav {

struct Db3Bag::Database {
  sqlite3* handle = nullptr;
  ~Database() { sqlite3_close(handle); }
};

namespace {

// One prepared statement, finalised however its scope is left.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      const std::string why = sqlite3_errmsg(db);
      sqlite3_finalize(stmt_);
      throw InputError(path + ": not a rosbag2 SQLite bag (" + why + ")");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  std::string text(int column) const {
    const unsigned char* t = sqlite3_column_text(stmt_, column);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

bool has_table(sqlite3* db, const char* name, const std::string& path) {
  Statement s(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?", path);
  sqlite3_bind_text(s.get(), 1, name, -1, SQLITE_STATIC);
  return sqlite3_step(s.get()) == SQLITE_ROW;
}

}  // namespace

Db3Bag::Db3Bag(const std::string& path) : db_(std::make_unique<Database>()), path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_->handle, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    throw InputError(path + ": cannot open as SQLite (" + std::string(sqlite3_errmsg(db_->handle)) + ")");
  }
  read_topics();
}

Db3Bag::Db3Bag(std::string_view bytes, const std::string& source) : db_(std::make_unique<Database>()), path_(source) {
  if (sqlite3_open_v2(":memory:", &db_->handle, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK ||
      sqlite3_deserialize(db_->handle, "main",
                          reinterpret_cast<unsigned char*>(const_cast<char*>(bytes.data())),  // read-only below
                          static_cast<sqlite3_int64>(bytes.size()), static_cast<sqlite3_int64>(bytes.size()),
                          SQLITE_DESERIALIZE_READONLY) != SQLITE_OK) {
    throw InputError(source + ": cannot open as SQLite (" + std::string(sqlite3_errmsg(db_->handle)) + ")");
  }
  read_topics();
}

void Db3Bag::read_topics() {
  const std::string& path = path_;
  if (!has_table(db_->handle, "topics", path) || !has_table(db_->handle, "messages", path)) {
    throw InputError(path + ": an SQLite file without rosbag2's topics and messages tables");
  }
  std::map<std::string, std::pair<std::string, std::string>> definitions;  // type -> encoding, text
  if (has_table(db_->handle, "message_definitions", path)) {
    Statement d(db_->handle, "SELECT topic_type, encoding, encoded_message_definition FROM message_definitions", path);
    while (sqlite3_step(d.get()) == SQLITE_ROW) definitions[d.text(0)] = {d.text(1), d.text(2)};
  }
  Statement t(db_->handle,
              "SELECT t.id, t.name, t.type, t.serialization_format, COUNT(m.id), MIN(m.timestamp), MAX(m.timestamp) "
              "FROM topics t LEFT JOIN messages m ON m.topic_id = t.id GROUP BY t.id ORDER BY t.id",
              path);
  while (sqlite3_step(t.get()) == SQLITE_ROW) {
    BagTopic topic;
    ids_.push_back(sqlite3_column_int64(t.get(), 0));
    topic.name = t.text(1);
    topic.type = t.text(2);
    topic.message_encoding = t.text(3);
    topic.messages = static_cast<uint64_t>(sqlite3_column_int64(t.get(), 4));
    topic.first_ns = static_cast<uint64_t>(sqlite3_column_int64(t.get(), 5));
    topic.last_ns = static_cast<uint64_t>(sqlite3_column_int64(t.get(), 6));
    if (const auto d = definitions.find(topic.type); d != definitions.end() && !d->second.second.empty()) {
      topic.schema_encoding = d->second.first;
      topic.schema = d->second.second;
    }
    topics_.push_back(std::move(topic));
  }
}

Db3Bag::~Db3Bag() = default;

void Db3Bag::for_each_message(std::size_t topic,
                              const std::function<void(uint64_t, std::span<const uint8_t>)>& each) const {
  Statement s(db_->handle, "SELECT timestamp, data FROM messages WHERE topic_id = ? ORDER BY timestamp, id", path_);
  sqlite3_bind_int64(s.get(), 1, ids_[topic]);
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(s.get(), 1));
    const int n = sqlite3_column_bytes(s.get(), 1);
    each(static_cast<uint64_t>(sqlite3_column_int64(s.get(), 0)), {data, static_cast<std::size_t>(n)});
  }
  if (rc != SQLITE_DONE)
    throw InputError(path_ + ": the messages table cannot be read (" + sqlite3_errmsg(db_->handle) + ")");
}

}  // namespace magnav
