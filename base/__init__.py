"""The ground floor every layer stands on: errors and warnings, where kinlog's files and caches live,
and atomic file writes. It imports nothing of kinlog's, so no layer above ever imports the API."""
