pages: 12
