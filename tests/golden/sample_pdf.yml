pages: 36
