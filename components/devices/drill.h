// The drill a master hands the operator: its `drill` parameter holds the events of the
// scenario's drill (docs/scenario-format.md) as a JSON array, one object an event, in the
// scenario's order, with the fields the scenario wrote:
//
//   [{"at": 1, "set": "pwr_switch", "to": 1},
//    {"at": 2, "press": "aah_button", "for": 0.3},
//    {"at": 3, "move": "right.qd[1]", "to": 0.3, "over": 0.5},
//    {"at": 4, "right": "flip pwr_switch on"}]
//
// "to" may also be true or false (1 or 0), "over" may be left out (a jump). The operator
// checks every event in initialisation by its script's rules (script.h) and reports the first
// it cannot play as "drill event K: message", K the event's 0-based position (the master
// points the message at the scenario's drill.script[K]).
#pragma once

#include <string_view>
#include <vector>

#include "script.h"

namespace lifeline::devices {

// The events as written; DrillError for text that is not such an array (the place is the
// event, or the drill as a whole for a JSON syntax error).
std::vector<DrillEvent> read_drill(std::string_view json);

// read_drill, then drill_script.
Script parse_drill(std::string_view json);

}  // namespace lifeline::devices
