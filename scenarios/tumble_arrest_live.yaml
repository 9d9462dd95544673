# The drill flown live by a person: tumble_arrest_hands with the scripted operator replaced by
# the tracker bridge. A headset-and-gloves bridge (or `lifeline stream SESSION.csv --to
# udp:127.0.0.1:47800`) sends packet.h's packets to the port; the trainee's hands and head
# drive the hands, the panel and the view, shown live in a window on the X display ($DISPLAY)
# as well as recorded. Run it against the wall clock:
#
#   lifeline run scenarios/tumble_arrest_live.yaml --realtime
#
# The same pass criteria judge the flight. session.csv records what the bridge delivered, so
# the flight can be replayed exactly: set the operator's source to trace:session.csv.
scenario: tumble_arrest_live
extends: tumble_arrest_hands.yaml
description: "The tumble-arrest drill flown live through the tracker bridge, seen in a window"

components:
  operator:
    parameters:
      source: "udp:127.0.0.1:47800"
      trace.output: session.csv
  view:
    parameters:
      window: true

drill: none
