// No recursion in flight code: reads the call graphs GCC writes with -fcallgraph-info=su
// (one .ci file per translation unit, built at -O0 so no call is optimised away), merges
// them, and reports every cycle (strongly connected component with more than one function,
// or a function calling itself). Functions with internal linkage are kept apart per file.
// Also prints the largest static stack frames. Ground code (a test tool).
//
//   fsw_callgraph_check DIR...   exit 0: acyclic; 1: recursion found; 2: no graph found
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::map<std::string, int> id;
  std::vector<std::string> label;
  std::vector<long> stack;
  std::vector<std::set<int>> out;
  auto node = [&](const std::string& name) {
    auto [it, fresh] = id.try_emplace(name, static_cast<int>(label.size()));
    if (fresh) {
      label.push_back(name);
      stack.push_back(0);
      out.emplace_back();
    }
    return it->second;
  };
  const std::regex node_re(R"re(^node: \{ title: "([^"]+)" label: "([^"]*)")re");
  const std::regex edge_re(R"re(^edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)")re");
  const std::regex bytes_re(R"re(\\n(\d+) bytes)re");
  int files = 0;
  for (int a = 1; a < argc; ++a) {
    if (!fs::exists(argv[a])) continue;
    for (const auto& e : fs::recursive_directory_iterator(argv[a])) {
      if (e.path().extension() != ".ci") continue;
      ++files;
      const std::string tu = e.path().filename().string();
      // Internal-linkage symbols (anonymous namespaces, static) are unique per file only.
      auto key = [&](const std::string& s) {
        return s.find("_GLOBAL__N") != std::string::npos || s.find('.') != std::string::npos
                   ? tu + ":" + s
                   : s;
      };
      std::ifstream in(e.path());
      std::string line;
      while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_search(line, m, node_re)) {
          const int n = node(key(m[1]));
          std::smatch b;
          const std::string lab = m[2];
          if (std::regex_search(lab, b, bytes_re)) stack[n] = std::max(stack[n], std::stol(b[1]));
          label[n] = lab.substr(0, lab.find("\\n"));
        } else if (std::regex_search(line, m, edge_re)) {
          const int from = node(key(m[1]));
          const int to = node(key(m[2]));
          out[static_cast<std::size_t>(from)].insert(to);
        }
      }
    }
  }
  if (files == 0) {
    std::cerr << "fsw_callgraph_check: no .ci call-graph files found\n";
    return 2;
  }
  // Tarjan's strongly connected components.
  const int n = static_cast<int>(label.size());
  std::vector<int> index(n, -1), low(n, 0), on(n, 0), st;
  int counter = 0, cycles = 0;
  std::function<void(int)> visit = [&](int v) {
    index[v] = low[v] = counter++;
    st.push_back(v);
    on[v] = 1;
    for (int w : out[v]) {
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] != index[v]) return;
    std::vector<int> comp;
    int w = -1;
    do {
      w = st.back();
      st.pop_back();
      on[w] = 0;
      comp.push_back(w);
    } while (w != v);
    if (comp.size() > 1 || out[v].count(v) != 0) {
      ++cycles;
      std::cerr << "recursion:";
      for (int c : comp) std::cerr << "\n  " << label[c];
      std::cerr << "\n";
    }
  };
  for (int v = 0; v < n; ++v)
    if (index[v] < 0) visit(v);
  std::vector<int> order(n);
  for (int v = 0; v < n; ++v) order[v] = v;
  std::sort(order.begin(), order.end(), [&](int x, int y) { return stack[x] > stack[y]; });
  std::cout << files << " translation units, " << n << " functions, " << cycles
            << " recursive cycles; largest frames (-O0):\n";
  for (int i = 0; i < std::min(n, 5); ++i)
    std::cout << "  " << stack[order[i]] << " bytes  " << label[order[i]] << "\n";
  return cycles == 0 ? 0 : 1;
}
