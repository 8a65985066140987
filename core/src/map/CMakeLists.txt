# Sources of the map module (added by that module's work).
