"""rsn: reproduction of Zhou & Wachs, "Finding a Needle in a Haystack"."""
