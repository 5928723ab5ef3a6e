#include "ratchet/rattlers.h"

#include <stdexcept>

namespace ratchet {

std::vector<std::uint8_t> find_rattlers(int n, const std::vector<int>& ci, const std::vector<int>& cj,
                                        const std::vector<int>& wall, int min_contacts) {
  if (n < 0 || ci.size() != cj.size() || (!wall.empty() && wall.size() != static_cast<std::size_t>(n)))
    throw std::invalid_argument("find_rattlers: contact arrays of different lengths, or wall counts not one per disk");
  const auto N = static_cast<std::size_t>(n);
  std::vector<int> degree(N, 0);
  for (std::size_t k = 0; k < N && !wall.empty(); ++k) degree[k] = wall[k];
  // CSR adjacency: removing a disk lowers its neighbours' degrees.
  std::vector<int> start(N + 1, 0), adj(2 * ci.size());
  for (std::size_t k = 0; k < ci.size(); ++k) {
    if (ci[k] < 0 || cj[k] < 0 || ci[k] >= n || cj[k] >= n)
      throw std::invalid_argument("find_rattlers: a contact names a disk outside 0..n-1");
    ++degree[static_cast<std::size_t>(ci[k])], ++degree[static_cast<std::size_t>(cj[k])];
    ++start[static_cast<std::size_t>(ci[k]) + 1], ++start[static_cast<std::size_t>(cj[k]) + 1];
  }
  for (std::size_t k = 0; k < N; ++k) start[k + 1] += start[k];
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < ci.size(); ++k) {
    adj[static_cast<std::size_t>(fill[static_cast<std::size_t>(ci[k])]++)] = cj[k];
    adj[static_cast<std::size_t>(fill[static_cast<std::size_t>(cj[k])]++)] = ci[k];
  }
  std::vector<std::uint8_t> out(N, 0);
  std::vector<int> stack;
  for (std::size_t k = 0; k < N; ++k)
    if (degree[k] < min_contacts) out[k] = 1, stack.push_back(static_cast<int>(k));
  while (!stack.empty()) {
    const auto k = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    for (int e = start[k]; e < start[k + 1]; ++e) {
      const auto j = static_cast<std::size_t>(adj[static_cast<std::size_t>(e)]);
      if (out[j]) continue;
      if (--degree[j] < min_contacts) out[j] = 1, stack.push_back(static_cast<int>(j));
    }
  }
  return out;
}

}  // namespace ratchet
