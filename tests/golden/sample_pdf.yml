engineering_pages: 23
pages: 9
