"""Text → sentences → key terms → parse trees."""
