# Sources of the planning module (added by that module's work).
