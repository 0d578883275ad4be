// A rosbag2 SQLite file (`.db3`) as a Bag (bag_poses.hpp): its `topics` table (name, type,
// serialization format), the `message_definitions` table's schemas where the file has one
// (Jazzy and later; before, only known pose types are decoded), and a topic's rows of the
// `messages` table in time order. Opened read-only: a bag being recorded is not changed.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/bag_poses.hpp"

namespace magnav {

class Db3Bag : public Bag {
 public:
  // Throws InputError naming the file for one that is no rosbag2 SQLite bag.
  explicit Db3Bag(const std::string& path);
  // The same for a file's bytes already in memory (they must outlive the bag); `source`
  // names it in messages.
  Db3Bag(std::string_view bytes, const std::string& source);
  ~Db3Bag() override;
  Db3Bag(const Db3Bag&) = delete;
  Db3Bag& operator=(const Db3Bag&) = delete;

  const std::vector<BagTopic>& topics() const override { return topics_; }
  void for_each_message(std::size_t topic,
                        const std::function<void(uint64_t, std::span<const uint8_t>)>& each) const override;

 private:
  struct Database;
  void read_topics();
  std::unique_ptr<Database> db_;
  std::string path_;
  std::vector<BagTopic> topics_;
  std::vector<int64_t> ids_;
};

}  // namespace magnav
