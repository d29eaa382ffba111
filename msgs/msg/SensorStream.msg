# Health of one input or one output stream of the sensor bridge.

# Input URI ("udp://0.0.0.0:10110") or published topic ("sensors/heading").
string name

# Receive time of the last good line / message; zero when none yet.
builtin_interfaces/Time last_received

# Seconds since last_received at the time of the report [s]; -1 when none yet.
float64 age_s

# True when nothing good arrived for longer than the configured stale time.
bool stale

# Lines (inputs) or messages (streams) accepted since start, and lines rejected.
uint64 received_count
uint64 rejected_count
