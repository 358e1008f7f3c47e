# tests of lib/synth (protocol, laws, signals, truth, whole sessions)
