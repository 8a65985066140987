# Sources of the metrics module (added by that module's work).
