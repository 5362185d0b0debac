// A DBC syntax check of our own (external readers are optional: see check_dbc_external.sh):
// every line is a known statement; every BO_ has SG_ lines; signals lie within the message
// length and do not overlap unless multiplexed apart; node, message and signal references in
// CM_, BA_ and VAL_ resolve. The checker is tested on broken files too, so it can fail.
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "can_frames/frames/dbc_writer.hpp"
#include "can_frames/frames/frame_table.hpp"

namespace zenith::can {
namespace {

struct Signal {
  std::string name;
  std::string multiplex;
  int start = 0;
  int length = 0;
};

struct Message {
  std::string name;
  int dlc = 0;
  std::vector<Signal> signals;
};

/// Everything wrong with a DBC text; empty when it passes.
std::vector<std::string> check_dbc(const std::string& text) {
  static const std::regex kBo(R"(^BO_ (\d+) ([A-Za-z_]\w*): (\d+) ([A-Za-z_]\w*)$)");
  static const std::regex kSg(
      R"(^ SG_ ([A-Za-z_]\w*)(?: (M|m\d+))? : (\d+)\|(\d+)@1([+-]) \((-?[\d.e+-]+),(-?[\d.e+-]+)\) )"
      R"(\[(-?[\d.e+-]+)\|(-?[\d.e+-]+)\] "[^"]*" ([A-Za-z_]\w*(?:,[A-Za-z_]\w*)*)$)");
  static const std::regex kCmBo(R"(^CM_ BO_ (\d+) "[^"]*";$)");
  static const std::regex kCmSg(R"(^CM_ SG_ (\d+) ([A-Za-z_]\w*) "[^"]*";$)");
  static const std::regex kCmBu(R"(^CM_ BU_ ([A-Za-z_]\w*) "[^"]*";$)");
  static const std::regex kCmGlobal(R"(^CM_ "[^"]*";$)");
  static const std::regex kBaMsg(R"(^BA_ "GenMsgCycleTime" BO_ (\d+) (\d+);$)");
  static const std::regex kVal(R"(^VAL_ (\d+) ([A-Za-z_]\w*)((?: \d+ "[^"]*")+) ;$)");
  static const std::regex kOther(
      R"(^(VERSION ""|NS_ :|\t[A-Z_]+|BS_:|BU_:( [A-Za-z_]\w*)+|BA_DEF_ .*;|BA_DEF_DEF_ .*;|BA_ "BusType" "CAN";)$)");

  std::vector<std::string> errors;
  std::set<std::string> nodes;
  std::map<unsigned long, Message> messages;
  std::set<std::string> message_names;
  Message* current = nullptr;
  unsigned long current_id = 0;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::smatch m;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (line.empty()) {
      current = nullptr;
      continue;
    }
    if (std::regex_match(line, m, kBo)) {
      current_id = std::stoul(m[1]);
      if (current_id > 0x7FF) errors.push_back(where + "id beyond 11 bits");
      if (messages.count(current_id)) errors.push_back(where + "duplicate id");
      if (!message_names.insert(m[2]).second) errors.push_back(where + "duplicate name");
      current = &messages[current_id];
      current->name = m[2];
      current->dlc = std::stoi(m[3]);
      if (current->dlc > 8) errors.push_back(where + "dlc > 8");
      if (!nodes.count(m[4])) errors.push_back(where + "unknown transmitter " + m[4].str());
    } else if (std::regex_match(line, m, kSg)) {
      if (current == nullptr) {
        errors.push_back(where + "SG_ outside a BO_");
        continue;
      }
      Signal s{m[1], m[2], std::stoi(m[3]), std::stoi(m[4])};
      if (s.length < 1 || s.start + s.length > 8 * current->dlc) {
        errors.push_back(where + s.name + " outside the message");
      }
      if (std::stod(m[8]) > std::stod(m[9])) errors.push_back(where + s.name + " min > max");
      std::stringstream receivers(m[10]);
      for (std::string r; std::getline(receivers, r, ',');) {
        if (!nodes.count(r)) errors.push_back(where + "unknown receiver " + r);
      }
      for (const Signal& t : current->signals) {
        if (t.name == s.name) errors.push_back(where + "duplicate signal " + s.name);
        const bool apart = !s.multiplex.empty() && !t.multiplex.empty() && s.multiplex != "M" &&
                           t.multiplex != "M" && s.multiplex != t.multiplex;
        const bool overlap = s.start < t.start + t.length && t.start < s.start + s.length;
        if (overlap && !apart) errors.push_back(where + s.name + " overlaps " + t.name);
      }
      current->signals.push_back(s);
    } else if (line.rfind("BU_:", 0) == 0 && std::regex_match(line, kOther)) {
      std::istringstream names(line.substr(4));
      for (std::string n; names >> n;) nodes.insert(n);
    } else if (std::regex_match(line, m, kCmBo) || std::regex_match(line, m, kBaMsg)) {
      if (!messages.count(std::stoul(m[1]))) errors.push_back(where + "unknown message");
    } else if (std::regex_match(line, m, kCmSg) || std::regex_match(line, m, kVal)) {
      const auto it = messages.find(std::stoul(m[1]));
      bool found = false;
      if (it != messages.end()) {
        for (const Signal& s : it->second.signals) found = found || s.name == m[2];
      }
      if (!found) errors.push_back(where + "unknown signal " + m[2].str());
    } else if (std::regex_match(line, m, kCmBu)) {
      if (!nodes.count(m[1])) errors.push_back(where + "unknown node " + m[1].str());
    } else if (!std::regex_match(line, kCmGlobal) && !std::regex_match(line, kOther)) {
      errors.push_back(where + "not a DBC statement: " + line);
    }
  }
  for (const auto& [id, message] : messages) {
    if (message.signals.empty()) errors.push_back(message.name + " has no SG_ lines");
    int muxes = 0;
    bool multiplexed = false;
    for (const Signal& s : message.signals) {
      muxes += s.multiplex == "M";
      multiplexed = multiplexed || (!s.multiplex.empty() && s.multiplex != "M");
    }
    if (muxes > 1 || (multiplexed && muxes == 0)) {
      errors.push_back(message.name + " multiplexing without one M");
    }
  }
  if (text.rfind("VERSION \"\"\n", 0) != 0) errors.push_back("does not start with VERSION");
  if (nodes.empty()) errors.push_back("no BU_ line");
  return errors;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

TEST(DbcSyntax, GeneratedFilePasses) {
  const std::string dbc = dbc_text(kDefaultNodeMap);
  EXPECT_EQ(join(check_dbc(dbc)), "");
}

TEST(DbcSyntax, EveryFrameTypeAndNodeHasItsMessage) {
  const std::string dbc = dbc_text(kDefaultNodeMap);
  for (const char* line :
       {"BO_ 0 NMT: 2 ACU", "BO_ 128 SYNC: 1 ACU", "BO_ 129 DRIVE1_EMCY: 8 DRIVE1",
        "BO_ 401 ENC1_POSITION: 4 ENC1", "BO_ 385 DRIVE1_STATUS: 6 DRIVE1",
        "BO_ 515 DRIVE3_COMMAND: 6 ACU", "BO_ 642 DRIVE2_VELOCITY: 8 DRIVE2",
        "BO_ 1427 ENC3_SDO_SERVER: 8 ENC3", "BO_ 1537 DRIVE1_SDO_CLIENT: 8 ACU",
        "BO_ 1809 ENC1_HEARTBEAT: 1 ENC1",
        " SG_ position : 0|32@1+ (1,0) [0|4294967295] \"counts\" ACU",
        " SG_ target_position : 16|32@1- (1,0) [-2147483648|2147483647] \"pu\" DRIVE3",
        " SG_ ccs M : 5|3@1+ (1,0) [0|7] \"\" DRIVE1", " SG_ data m1 : 32|32@1+",
        " SG_ abort_code m4 : 32|32@1+", "BU_: ACU DRIVE1 DRIVE2 DRIVE3 ENC1 ENC2 ENC3",
        "VAL_ 0 command 1 \"start\" 2 \"stop\" 128 \"enter_pre_operational\" 129 \"reset_node\" "
        "130 \"reset_communication\" ;",
        "VAL_ 1793 state 0 \"boot_up\" 4 \"stopped\" 5 \"operational\" 127 \"pre_operational\" ;",
        "BA_ \"GenMsgCycleTime\" BO_ 401 10;"}) {
    EXPECT_NE(dbc.find(line), std::string::npos) << line;
  }
}

TEST(DbcSyntax, CheckerRejectsBrokenFiles) {
  const std::string head = "VERSION \"\"\n\nNS_ :\n\tCM_\n\nBS_:\n\nBU_: ACU ENC1\n\n";
  const std::pair<std::string, std::string> broken[] = {
      {"BO_ 401 ENC1_POSITION: 4 ENC1\n", "has no SG_ lines"},
      {"BO_ 401 P: 4 ENC1\n SG_ a : 24|16@1+ (1,0) [0|1] \"\" ACU\n", "outside the message"},
      {"BO_ 401 P: 4 ENC1\n SG_ a : 0|16@1+ (1,0) [0|1] \"\" ACU\n"
       " SG_ b : 8|16@1+ (1,0) [0|1] \"\" ACU\n",
       "b overlaps a"},
      {"BO_ 401 P: 8 ENC1\n SG_ c M : 0|8@1+ (1,0) [0|1] \"\" ACU\n"
       " SG_ a m1 : 8|8@1+ (1,0) [0|1] \"\" ACU\n SG_ b m1 : 8|8@1+ (1,0) [0|1] \"\" ACU\n",
       "b overlaps a"},
      {"BO_ 401 P: 4 ENC9\n SG_ a : 0|8@1+ (1,0) [0|1] \"\" ACU\n", "unknown transmitter"},
      {"BO_ 401 P: 4 ENC1\n SG_ a : 0|8@1+ (1,0) [0|1] \"\" ACU\n\nVAL_ 401 b 0 \"x\" ;\n",
       "unknown signal b"},
      {"BO_ 401 P: 4 ENC1\n SG_ a : 0|8@0+ (1,0) [0|1] \"\" ACU\n", "not a DBC statement"},
      {"BO_ 4010 P: 4 ENC1\n SG_ a : 0|8@1+ (1,0) [0|1] \"\" ACU\n", "id beyond 11 bits"},
  };
  for (const auto& [body, error] : broken) {
    EXPECT_NE(join(check_dbc(head + body)).find(error), std::string::npos) << body;
  }
  // The same head with a good message passes, so the cases above fail for their own reason.
  EXPECT_EQ(join(check_dbc(head + "BO_ 401 P: 4 ENC1\n SG_ a : 0|8@1+ (1,0) [0|1] \"\" ACU\n")),
            "");
}

}  // namespace
}  // namespace zenith::can
