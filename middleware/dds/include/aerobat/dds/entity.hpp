#pragma once
/// \file entity.hpp
/// Owning handle of one Cyclone DDS entity (participant, topic, reader, writer, waitset):
/// dds_delete() on destruction, movable, not copyable. Deleting an entity deletes its children.
///
/// Threads: an Entity is used by one thread at a time (the owner's); Cyclone itself is
/// thread-safe, the wrapper adds no shared state.

#include <utility>

#include <dds/dds.h>

namespace aerobat::dds {

class Entity {
 public:
  Entity() noexcept = default;
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}
  ~Entity() { reset(); }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& o) noexcept : handle_(std::exchange(o.handle_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      handle_ = std::exchange(o.handle_, 0);
    }
    return *this;
  }

  [[nodiscard]] dds_entity_t get() const noexcept { return handle_; }
  [[nodiscard]] explicit operator bool() const noexcept { return handle_ > 0; }
  void reset() noexcept {
    if (handle_ > 0) (void)dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

}  // namespace aerobat::dds
