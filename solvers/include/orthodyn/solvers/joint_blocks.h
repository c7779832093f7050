#pragma once

#include <Eigen/Core>
#include <vector>

namespace orthodyn {

/// One dense block per joint (its rows against its bodies' coordinates, column-major), all in one
/// contiguous array in joint order: a pass over the joints walks memory forward instead of
/// visiting a heap allocation per joint, which is what keeps the cost per body flat on long chains.
class JointBlocks {
 public:
  /// Room for `blocks` blocks of `entries` entries in all, so that adding them allocates exactly
  /// that, where a growing array keeps up to twice what it holds.
  void Reserve(size_t blocks, size_t entries) {
    offset_.reserve(blocks);
    rows_.reserve(blocks);
    cols_.reserve(blocks);
    storage_.reserve(entries);
  }
  /// Appends joint j's block, zero-filled (j = the number of blocks added so far).
  void Add(Eigen::Index rows, Eigen::Index cols) {
    offset_.push_back(static_cast<Eigen::Index>(storage_.size()));
    rows_.push_back(rows);
    cols_.push_back(cols);
    storage_.resize(storage_.size() + static_cast<size_t>(rows * cols), 0.0);
  }
  Eigen::Map<Eigen::MatrixXd> operator[](size_t j) {
    return {storage_.data() + offset_[j], rows_[j], cols_[j]};
  }
  Eigen::Map<const Eigen::MatrixXd> operator[](size_t j) const {
    return {storage_.data() + offset_[j], rows_[j], cols_[j]};
  }
  size_t size() const { return offset_.size(); }

 private:
  std::vector<double> storage_;
  std::vector<Eigen::Index> offset_, rows_, cols_;
};

}  // namespace orthodyn
