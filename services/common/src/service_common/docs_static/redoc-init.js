// Starts ReDoc on /redoc (service_common.docs) with the OpenAPI URL of this script tag's data.
"use strict";
(function () {
  const settings = document.currentScript.dataset;
  // ReDoc renders only once the document has loaded; earlier it stays at "Loading...".
  window.addEventListener("DOMContentLoaded", function () {
    Redoc.init(
      settings.openapiUrl,
      { expandResponses: "200,201", jsonSampleExpandLevel: 3 },
      document.getElementById("redoc"),
    );
  });
})();
